# expect: {file}:4:9: swimmer.body: expected one of: tapered, uniform; got 'eel'
kind: rft
swimmer:
  body: eel
rft: {}
