# expect: 74 | open_triangle.obj | not closed
kind: vacuum
time: {duration: 0.01}
swimmer: {mesh: ../meshes/open_triangle.obj, scale: 0.001}
