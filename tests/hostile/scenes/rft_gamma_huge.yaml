# expect: 65 | rft.body_law.gamma: must be
kind: rft
swimmer: {}
rft: {body_law: {gamma: 1e300}}
