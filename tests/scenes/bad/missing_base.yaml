# expect: {file}:2:7: base: parent scene 'nowhere.yaml' not found (looked for {dir}/nowhere.yaml)
base: nowhere.yaml
kind: grains
