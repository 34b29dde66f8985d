(controller
  (creature sims)
  (operators + -)
  (dof left-shoulder-y# time))
