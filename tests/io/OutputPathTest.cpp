#include "tread/io/OutputPath.hpp"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <iterator>

#include <gtest/gtest.h>

#include "TestData.hpp"

namespace tread {
namespace {

namespace fs = std::filesystem;

struct Tree {
  test::TempDir tmp;
  fs::path bag = tmp / "bag";
  fs::path db3 = tmp / "bag" / "bag_0.db3";
  fs::path sensor = tmp / "sensor.yaml";
  Tree() {
    fs::create_directory(bag);
    test::writeBytes(db3, "db");
    test::writeBytes(sensor, "s");
  }
  PathCheck inputs() const {
    PathCheck c;
    c.input("--bag", bag.string(), InputKind::FileOrBag).input("--sensor", sensor.string());
    return c;
  }
};

TEST(PathCheck, RefusesAnInputByLinkHardLinkOrAnotherSpelling) {
  Tree t;
  fs::create_symlink(t.sensor, t.tmp / "link.yaml");
  fs::create_hard_link(t.sensor, t.tmp / "hard.yaml");
  const fs::path spelled = t.tmp / "bag" / ".." / "sensor.yaml";
  for (const fs::path& out : {t.sensor, t.tmp / "link.yaml", t.tmp / "hard.yaml", spelled, t.db3}) {
    const Status s = t.inputs().output("--out", out.string()).check();
    EXPECT_EQ(s.code(), StatusCode::BadInput) << out;
    EXPECT_NE(s.message().find("--out " + out.string()), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("input"), std::string::npos) << s.message();
  }
  EXPECT_TRUE(t.inputs().output("--out", (t.tmp / "new").string()).check().isOk());
  EXPECT_EQ(test::readBytes(t.sensor), "s");
}

TEST(PathCheck, RefusesAnOutputInsideAnInputBagOrFolder) {
  Tree t;
  for (const auto kind : {OutputKind::File, OutputKind::NewFolder}) {
    const Status s = t.inputs().output("OUT", (t.bag / "out").string(), kind).check();
    EXPECT_EQ(s.code(), StatusCode::BadInput);
    EXPECT_NE(s.message().find("inside the input bag folder --bag " + t.bag.string()), std::string::npos)
        << s.message();
  }
  const Status same = t.inputs().output("OUT", t.bag.string(), OutputKind::NewFolder).check();
  EXPECT_EQ(same.code(), StatusCode::BadInput);
  // Inside a dataset, truth or store folder, at any depth: its reader would take the file for one of its own
  // (a "frame" among the frames). Beside it is fine.
  fs::create_directory(t.bag / "frames");
  for (const fs::path& out : {t.bag / "p.tbt", t.bag / "frames" / "new.bin"}) {
    PathCheck dataset;
    const Status s =
        dataset.input("--casia", t.bag.string(), InputKind::Folder).output("--out", out.string()).check();
    EXPECT_EQ(s.code(), StatusCode::BadInput) << out;
    EXPECT_NE(s.message().find("inside the input folder --casia " + t.bag.string()), std::string::npos)
        << s.message();
  }
  PathCheck beside;
  beside.input("--casia", t.bag.string(), InputKind::Folder).output("--out", (t.tmp / "p.tbt").string());
  EXPECT_TRUE(beside.check().isOk());
}

TEST(PathCheck, RefusesANewBagInsideAnyBagFolder) {
  Tree t;
  test::writeBytes(t.bag / "metadata.yaml", "m");
  fs::create_directory(t.bag / "truth");
  // `simulate --out B/sub`: B is no input of simulate, but a bag in a bag is not a bag any more.
  for (const fs::path& out : {t.bag / "sub", t.bag / "truth" / "sub"}) {
    const Status s = PathCheck().output("--out", out.string(), OutputKind::NewFolder).check();
    EXPECT_EQ(s.code(), StatusCode::BadInput) << out;
    EXPECT_NE(s.message().find("inside the bag folder " + t.bag.string()), std::string::npos) << s.message();
  }
  EXPECT_TRUE(PathCheck().output("--out", (t.tmp / "b2").string(), OutputKind::NewFolder).check().isOk());
}

TEST(PathCheck, AnOutputThatMustBeNewIsRefusedWhenItExistsWithTheAdviceGiven) {
  Tree t;
  const fs::path f = t.tmp / "edited.yaml";
  test::writeBytes(f, "edited by hand");
  EXPECT_TRUE(PathCheck().output("--out", f.string(), OutputKind::File).check().isOk());
  Status s = PathCheck().output("--out", f.string(), OutputKind::NewFile, "give --force").check();
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("already exists"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("(give --force)"), std::string::npos) << s.message();
  // A folder made new, before any work: without advice, a new path is asked for.
  s = PathCheck().output("--out", t.bag.string(), OutputKind::NewFolder).check();
  EXPECT_EQ(s.code(), StatusCode::BadInput);
  EXPECT_NE(s.message().find("(give a new path)"), std::string::npos) << s.message();
  EXPECT_TRUE(PathCheck().output("--out", (t.tmp / "new.yaml").string(), OutputKind::NewFile).check().isOk());
}

TEST(PathCheck, RefusesTheSameOutputTwice) {
  Tree t;
  const std::string f = (t.tmp / "f.tbt").string();
  const Status fresh = t.inputs().output("--out", f).output("--csv", f).check();
  EXPECT_EQ(fresh.code(), StatusCode::BadInput);
  EXPECT_NE(fresh.message().find("--csv " + f + ": is also --out " + f), std::string::npos)
      << fresh.message();
  test::writeBytes(f, "x");
  fs::create_symlink(f, t.tmp / "g.tbt");
  EXPECT_EQ(t.inputs().output("--out", f).output("--csv", (t.tmp / "g.tbt").string()).check().code(),
            StatusCode::BadInput);
  EXPECT_TRUE(t.inputs().output("--out", f).output("--csv", (t.tmp / "f.csv").string()).check().isOk());
}

TEST(PathCheck, RefusesAnOutputThatIsNotARegularFile) {
  Tree t;
  const fs::path fifo = t.tmp / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  // A socket bound in the folder.
  const fs::path sock = t.tmp / "sock";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const bool have_socket = sock.string().size() < sizeof(addr.sun_path);
  if (have_socket) {
    std::strncpy(addr.sun_path, sock.c_str(), sizeof(addr.sun_path) - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  }
  std::vector<fs::path> outs = {fifo, t.tmp.path(), "/dev/null"};
  if (have_socket) outs.push_back(sock);
  for (const fs::path& out : outs) {
    const Status s = t.inputs().output("--out", out.string()).check();
    EXPECT_EQ(s.code(), StatusCode::BadInput) << out;
    EXPECT_NE(s.message().find("not a regular file"), std::string::npos) << s.message();
  }
  ::close(fd);
  EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

TEST(PathCheck, RefusesAnInputThatIsNotWhatItsOptionExpects) {
  Tree t;
  const fs::path fifo = t.tmp / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  fs::create_symlink("loop.yaml", t.tmp / "loop.yaml");
  const std::vector<std::tuple<PathCheck, std::string, std::string>> cases = {
      {PathCheck().input("--sensor", fifo.string()), fifo.string(), "FIFO"},
      {PathCheck().input("--sensor", "/dev/null"), "/dev/null", "device"},
      {PathCheck().input("--sensor", t.bag.string()), t.bag.string(), "folder, not a file"},
      {PathCheck().input("--bag", fifo.string(), InputKind::FileOrBag), fifo.string(), "FIFO"},
      {PathCheck().input("--casia", t.sensor.string(), InputKind::Folder), t.sensor.string(), "not a folder"},
      {PathCheck().input("--calib", (t.tmp / "loop.yaml").string()), "loop.yaml", "symbolic link loop"},
  };
  for (const auto& [check, path, what] : cases) {
    const Status s = check.check();
    EXPECT_EQ(s.code(), StatusCode::BadInput) << path;
    EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
  }
  // An absent input is left to its loader (which knows what the file is for); a bag may be a folder.
  EXPECT_TRUE(PathCheck().input("--sensor", (t.tmp / "absent").string()).check().isOk());
  EXPECT_TRUE(t.inputs().check().isOk());
}

TEST(PathCheck, RefusesAnOutputWithoutAWritableFolder) {
  Tree t;
  const Status missing = t.inputs().output("--plot", (t.tmp / "absent" / "p.png").string()).check();
  EXPECT_EQ(missing.code(), StatusCode::BadInput);
  EXPECT_NE(missing.message().find("does not exist"), std::string::npos) << missing.message();
  const Status file = t.inputs().output("--plot", (t.sensor / "p.png").string()).check();
  EXPECT_EQ(file.code(), StatusCode::BadInput);
  if (::geteuid() != 0) {  // root writes anyway
    fs::create_directory(t.tmp / "ro");
    fs::permissions(t.tmp / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    const Status ro = t.inputs().output("--out", (t.tmp / "ro" / "o").string()).check();
    EXPECT_NE(ro.message().find("not writable"), std::string::npos) << ro.message();
    fs::permissions(t.tmp / "ro", fs::perms::owner_all);
  }
  // A folder whose permission bits allow writing to root but whose file system makes no files: refused by
  // name before any work, as a folder output or a file output (for another user the bits refuse it already);
  // nothing is left in a writable folder.
  if (fs::is_directory("/proc")) {
    const std::string why =
        ::geteuid() == 0 ? "--out /proc/tread-out: cannot create a file in folder /proc" : "is not writable";
    for (OutputKind kind : {OutputKind::File, OutputKind::NewFolder}) {
      const Status proc = PathCheck().output("--out", "/proc/tread-out", kind).check();
      EXPECT_EQ(proc.code(), StatusCode::BadInput);
      EXPECT_NE(proc.message().find(why), std::string::npos) << proc.message();
    }
  }
  EXPECT_TRUE(t.inputs().output("--out", (t.tmp / "new").string(), OutputKind::NewFolder).check());
  const size_t entries = static_cast<size_t>(std::distance(fs::directory_iterator(t.tmp.path()), {}));
  EXPECT_TRUE(t.inputs().output("--out", (t.tmp / "o.tbt").string()).check());
  EXPECT_EQ(static_cast<size_t>(std::distance(fs::directory_iterator(t.tmp.path()), {})), entries);
}

TEST(PathCheck, ABagNamedByItsStorageFileIsItsWholeFolder) {
  Tree t;
  test::writeBytes(t.bag / "metadata.yaml", "m");
  fs::create_directory(t.bag / "truth");
  test::writeBytes(t.bag / "truth" / "labels.tbt", "l");
  PathCheck by_file;
  by_file.input("--bag", t.db3.string(), InputKind::FileOrBag);
  // metadata.yaml and the truth beside the storage file are the bag too, and so is a new file among them.
  for (const fs::path& out : {t.bag / "metadata.yaml", t.bag / "truth" / "labels.tbt", t.bag / "new.tbt"}) {
    PathCheck c = by_file;
    const Status s = c.output("--out", out.string()).check();
    EXPECT_EQ(s.code(), StatusCode::BadInput) << out;
    EXPECT_NE(s.message().find("--bag " + t.db3.string()), std::string::npos) << s.message();
  }
  // Through a link to the storage file: the bag is the folder the file lies in, not the link's.
  fs::create_symlink(t.db3, t.tmp / "link.db3");
  const Status linked = PathCheck()
                            .input("--bag", (t.tmp / "link.db3").string(), InputKind::FileOrBag)
                            .output("--out", (t.bag / "new.tbt").string())
                            .check();
  EXPECT_EQ(linked.code(), StatusCode::BadInput);
  EXPECT_NE(linked.message().find("inside the input bag folder --bag " + (t.tmp / "link.db3").string()),
            std::string::npos)
      << linked.message();
  // A lone storage file (no metadata.yaml beside it) protects only itself: a report beside it is fine.
  const fs::path lone = t.tmp / "lone.mcap";
  test::writeBytes(lone, "mcap");
  EXPECT_TRUE(PathCheck()
                  .input("--bag", lone.string(), InputKind::FileOrBag)
                  .output("--out", (t.tmp / "report.tbt").string())
                  .check());
}

TEST(PathCheck, AnOutputOfOneFormatIsNamedForIt) {
  Tree t;
  const std::string jpg = (t.tmp / "plot.jpg").string();
  const Status wrong = t.inputs().output("--out", jpg).extension("--out", jpg, ".png", "a PNG image").check();
  EXPECT_EQ(wrong.code(), StatusCode::BadInput);
  EXPECT_EQ(wrong.message(), "--out " + jpg + ": writes a PNG image, so its name must end in .png");
  // ".png" alone names no file; the case of the extension does not matter; an option not given is skipped.
  const std::string bare = (t.tmp / ".png").string();
  EXPECT_FALSE(t.inputs().output("--out", bare).extension("--out", bare, ".png", "a PNG image").check());
  const std::string upper = (t.tmp / "plot.PNG").string();
  EXPECT_TRUE(t.inputs().output("--out", upper).extension("--out", upper, ".png", "a PNG image").check());
  EXPECT_TRUE(PathCheck().extension("--roc", "", ".png", "a PNG image").check());
}

TEST(PathCheck, AFolderOutputWithATrailingSlashGoesIntoItsParent) {
  Tree t;
  // "OUT/" names the folder OUT: its parent must exist, OUT itself is what the command makes.
  EXPECT_TRUE(t.inputs().output("OUT", (t.tmp / "out").string() + "/", OutputKind::NewFolder).check());
  const Status missing =
      t.inputs().output("OUT", (t.tmp / "absent" / "out").string() + "/", OutputKind::NewFolder).check();
  EXPECT_EQ(missing.code(), StatusCode::BadInput);
  EXPECT_NE(missing.message().find("folder " + (t.tmp / "absent").string() + " does not exist"),
            std::string::npos)
      << missing.message();
}

}  // namespace
}  // namespace tread
