(controller
  (creature octopus)
  (operators + abs)
  (dof a 1))
