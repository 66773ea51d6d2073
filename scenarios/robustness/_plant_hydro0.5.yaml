# The plant's added mass and damping scaled by 0.5; the controllers keep the nominal values.
labels: {plant: "added mass and damping x0.5"}
components:
  plant:
    parameters:
      added_mass: [10.942714548598326, 115.35595698168473, 115.35595698168473, 0.0, 17.33327817606518, 17.33327817606518]
      D_lin: [5.0, 25.0, 25.0, 1.0, 10.0, 10.0]
      D_quad: [10.062913968529806, 201.2582793705961, 201.2582793705961, 0.5, 34.166666666666664, 34.166666666666664]
