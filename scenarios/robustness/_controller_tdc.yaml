# The time-delay controller of the paper base (M_bar = diag of M_RB): nothing to change.
labels: {controller: TDC}
