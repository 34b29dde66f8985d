(controller
  (operators + abs)
  (dof a 1))
