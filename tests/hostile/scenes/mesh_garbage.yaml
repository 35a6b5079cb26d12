# expect: 74 | garbage.obj | mesh
kind: vacuum
time: {duration: 0.01}
swimmer: {mesh: ../meshes/garbage.obj, scale: 0.001}
