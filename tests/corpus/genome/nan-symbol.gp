(+ time nan)
