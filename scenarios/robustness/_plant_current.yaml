# Nominal plant in the paper's ocean current, (0.7071, 0.7071, 0) m/s in NED, starting at rest.
labels: {plant: "current (0.7071, 0.7071, 0) m/s"}
components:
  plant:
    parameters:
      current: [0.7071, 0.7071, 0.0]
