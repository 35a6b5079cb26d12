# expect: 65 | rft.body_law.C_S: must be
kind: rft
swimmer: {}
rft: {body_law: {C_S: -1}}
