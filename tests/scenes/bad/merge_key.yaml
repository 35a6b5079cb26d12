# expect: {file}:6:3: <<: YAML merge keys ('<<') are not supported; put the shared values in another scene file and write 'base: that.yaml' instead
defaults: &d
  duration: 0.1
kind: grains
time:
  <<: *d
