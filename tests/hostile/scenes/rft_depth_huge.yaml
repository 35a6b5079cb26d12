# expect: 65 | rft.depth: must be
kind: rft
swimmer: {}
rft: {depth: 1e300}
