(+
	1
	(sqrt 3))
