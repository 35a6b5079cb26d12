# expect: {file}:4:3: time.duratoin: unknown key; did you mean 'duration'? (valid keys in 'time': duration, dt, steps_per_contact, min_steps_per_contact, impact_speed, neighbour_skin)
kind: grains
time:
  duratoin: 0.1
grains:
  positions: [[0.01, 0.01, 0.01]]
