# expect: 74 | nan_vertex.obj | vertex
kind: vacuum
time: {duration: 0.01}
swimmer: {mesh: ../meshes/nan_vertex.obj, scale: 0.001}
