# expect: 65 | container.size[0]: must be
kind: bed
container: {size: [1e3, 1e3, 1e3]}
