# The plant's added mass and damping scaled by 1.5; the controllers keep the nominal values.
labels: {plant: "added mass and damping x1.5"}
components:
  plant:
    parameters:
      added_mass: [32.82814364579498, 346.0678709450542, 346.0678709450542, 0.0, 51.999834528195535, 51.999834528195535]
      D_lin: [15.0, 75.0, 75.0, 3.0, 30.0, 30.0]
      D_quad: [30.188741905589417, 603.7748381117883, 603.7748381117883, 1.5, 102.5, 102.5]
