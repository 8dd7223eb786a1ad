# CASIA VLP-16 road / curb labels (../shared/data/casia-curb-vlp16/README.md): road is traversable, a curb is an
# obstacle, unlabelled points and sensor noise are left out of the figures. doc/eval.md describes the format.
dataset: casia
traversable: [0]
obstacle: [1]
ignored: [-1, 2]
names: {-1: unlabelled, 0: road, 1: curb, 2: noise}
