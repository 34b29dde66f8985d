(controller
  (creature sims)
  (operators + - *)
  (dof left-should,eR-z (* 0.5 time))
  (dof left-shoulder-y 0.25))
