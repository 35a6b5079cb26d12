# expect: 65 | pour.target_height: must be
kind: bed
container: {size: [0.02, 0.02, 0.02]}
pour: {target_height: -1}
