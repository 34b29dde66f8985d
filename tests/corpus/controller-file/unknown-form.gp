(controller (creature sims) (operators +)
  (dof a 1)
  (colour blue))
