# The plant with the nominal hydrodynamics of docs/plant.md.
labels: {plant: nominal}
