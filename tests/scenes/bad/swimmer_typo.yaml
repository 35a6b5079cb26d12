# expect: {file}:5:3: swimmer.frequncy: unknown key; did you mean 'frequency'? (valid keys in 'swimmer': body, mesh, scale, segments, mass, a_over_lambda, frequency, periods, incline_deg, heading_deg, position, actuation_start, solver, solver_iterations, depth, coupling_substeps, active_margin, max_tracking_error, steps_per_cycle)
kind: vacuum
swimmer:
  body: tapered
  frequncy: 4
