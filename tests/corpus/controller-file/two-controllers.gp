(controller (creature sims) (operators +) (dof a 1))
(controller (creature sims) (operators +) (dof a 1))
