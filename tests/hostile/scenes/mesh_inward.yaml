# expect: 74 | inward.obj | inward
kind: vacuum
time: {duration: 0.01}
swimmer: {mesh: ../meshes/inward.obj, scale: 0.001}
