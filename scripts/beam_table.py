"""Reads tread's beam tables (doc/formats.md: one row per scan, one value per bin and column) for the eval
scripts. Standard library only, so that the scripts run wherever python3 does."""
import array
import struct


def read(path):
    """Returns (beam_count, {stamp_ns: {column: values}}); u8 columns as bytes, f32 columns as array('f')."""
    data = open(path, "rb").read()
    (h,) = struct.unpack_from("<I", data, 8)
    head = data[12:12 + h].decode()
    n = int(head.split("beam_count:")[1].split()[0])
    cols = [(c.split("name:")[1].split(",")[0].strip(), c.split("type:")[1].split("}")[0].strip())
            for c in head.split("columns:")[1].split("meta:")[0].split("{")[1:]]
    rec = 8 + sum(n * (1 if t == "u8" else 4) for _, t in cols)
    out, off = {}, 12 + h
    while off + rec <= len(data):
        row, o = {}, off + 8
        for name, t in cols:
            size = n * (1 if t == "u8" else 4)
            row[name] = data[o:o + size] if t == "u8" else array.array("f", data[o:o + size])
            o += size
        out[struct.unpack_from("<q", data, off)[0]] = row
        off += rec
    return n, out
