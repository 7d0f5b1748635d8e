$ included by corpus/include_tree.bdf
MAT1           1   7.+10             0.3  2700.0
PBEAM          1       1   0.001    1.-7    1.-7            2.-7     0.0
