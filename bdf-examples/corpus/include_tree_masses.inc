$ included by corpus/include_tree.bdf
CONM2         40       5             1.5     0.0     0.0     0.2
