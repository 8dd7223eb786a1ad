# tread train parameters for the CASIA car's VLP-16 (data/robots/casia_vehicle.yaml names this file for its
# sensor, so `tread train` takes it without --config). Every key left out keeps its default
# (svdd/config/training.yaml).
#
# subsample: 20,000 samples instead of the default 5,000. The selection keeps the cell that accepts 99.7 % of
#   the held-out samples with the smallest volume, so a boundary's edge is set by the 0.3 % tail of its
#   samples: 15 of 5,000, 60 of 20,000. This car stands still, and its corridor gives about 42,600 samples of
#   one road from 63 frames; on 5,000 of them the kerb specificity on the labelled frames moved with the
#   subsample's seed alone from 0.87 to 0.91 (AUC 0.950-0.971, six seeds), on 20,000 within 0.895-0.906
#   (doc/svdd.md, "Development figures on CASIA"). Training takes about 5 s. The default stays 5,000 for
#   robots that drive: on the simulated campus 20,000 cost 2.2 points of specificity for 6-10 times the
#   training time (doc/svdd.md, "Subsample size").
subsample: 20000
