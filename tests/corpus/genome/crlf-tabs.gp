(+	(abs time)
	(* 2	(angle z left-shoulder)))
