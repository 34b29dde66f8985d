(min time
  ﻿(neg 1.5))
