# plant: PlantModel and its models, NoiseSource, PlantSimulator (pure), the
# plant node shell, and resbed-plant.
resbed_process(LIBRARY resbed_plant_lib EXECUTABLE resbed-plant)
