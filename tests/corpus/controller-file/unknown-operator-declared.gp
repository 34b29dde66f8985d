(controller (creature sims)
  (operators + sqrt)
  (dof a 1))
