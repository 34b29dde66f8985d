(controller (creature sims) (operators + abs)
  (dof a
    (+ 1)))
