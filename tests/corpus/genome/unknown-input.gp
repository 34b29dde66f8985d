(+ (pos q root) 1)
