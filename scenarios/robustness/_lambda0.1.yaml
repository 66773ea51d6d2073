# lambda = 0.1 s: macro step and controller sample period.
step: 0.1
