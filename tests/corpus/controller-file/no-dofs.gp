(controller (creature sims) (operators +))
