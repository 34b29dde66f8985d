(+ time
   1e400)
