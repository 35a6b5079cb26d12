# expect: {file}:4:9: bed.file: file 'no_such_bed.h5' not found (looked for {dir}/no_such_bed.h5)
kind: grains
bed:
  file: no_such_bed.h5
