# expect: 74 | empty.obj | mesh
kind: vacuum
time: {duration: 0.01}
swimmer: {mesh: ../meshes/empty.obj, scale: 0.001}
