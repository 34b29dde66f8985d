(+ (abs time)
   (* 2 (pos y root)