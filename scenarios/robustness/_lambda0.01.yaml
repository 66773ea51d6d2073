# lambda = 0.01 s: macro step and controller sample period.
step: 0.01
