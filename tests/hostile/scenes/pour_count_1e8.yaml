# expect: 65 | pour.count: | GB
kind: bed
pour: {count: 100000000}
