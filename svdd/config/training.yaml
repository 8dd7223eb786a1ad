# tread train parameters (doc/svdd.md). Every key is optional; these are the defaults.
moving_features: [d, score, residual]  # the moving model's feature vector (needs d: the rolling window is warm);
                                     # chosen by the comparison in doc/svdd.md, "Accuracy" ("Feature vectors")
single_scan_features: [residual, step]  # the single_scan model (no d: cold start, a robot standing still)
subsample: 5000        # samples per model after seeded subsampling (uniform over the drive, kept in time order)
min_samples: 500       # a model with fewer samples is not trained; the manifest records why
selection:
  gammas: [0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0]  # RBF widths in scaled units (each feature's robust sigma is 1)
  nus: [0.0005, 0.001, 0.002, 0.003, 0.01] # held-out acceptance is at most about 1 - nu, so values <= 0.003
  folds: 5               # contiguous blocks of time: neighbouring scans are correlated
  min_acceptance: 0.997  # held-out acceptance a cell needs; among those the smallest volume wins (Tax and Duin)
  min_heldout: 5000      # held-out samples in all that can resolve 0.997 (0.3 % of 5000 is 15)
  volume_points: 200000  # seeded uniform Monte-Carlo points in the box B (the same for every cell)
  box_quantile: 0.999    # B spans each scaled feature to this quantile of the training samples ...
  box_widen: 0.5         # ... widened by this fraction of its span on each side that is a face
  threads: 2             # CV cells trained in parallel
  mirror_deviations: true  # train on the mirror images of the folded deviations too (sqrt(d), sqrt(r), score:
                           # magnitudes of one signed deviation, whose centre is 0): keeps the most floor-like
                           # beams inside the boundary; step is a range and is not mirrored. doc/svdd.md,
                           # "Mirrored deviations"
