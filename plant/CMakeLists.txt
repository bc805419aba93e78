# plant: PlantModel and its models, NoiseSource, PlantSimulator (pure), the
# plant node shell, and resbed-plant. The plant kind `fmu` (plant/fmu/) reads
# FMUs with libzip and pugixml and loads their libraries with dlopen.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(pugixml REQUIRED)
resbed_process(LIBRARY resbed_plant_lib EXECUTABLE resbed-plant
               PRIVATE_LIBS PkgConfig::LIBZIP pugixml::pugixml ${CMAKE_DL_LIBS})
