(+ time
   +nan.0)
