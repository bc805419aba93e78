# python: the agent kind `python` and the attack kind `python`, user code in
# Python run by an interpreter embedded in the process (pybind11 embed).
# The interpreter is Debian's /usr/bin/python3 (3.11) and its libpython,
# never another python3 first on PATH: Python_EXECUTABLE is pinned to it,
# and the interpreter starts with that program name (embedded_python.cpp).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the interpreter whose libpython resbed embeds")
find_package(Python 3.11 EXACT REQUIRED COMPONENTS Interpreter Development.Embed)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER sources EXCLUDE REGEX "/tests/")
add_library(resbed_python STATIC ${sources})
target_include_directories(resbed_python PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(resbed_python PUBLIC resbed_core PRIVATE pybind11::embed)
target_compile_definitions(resbed_python PRIVATE RESBED_PYTHON_EXECUTABLE="${Python_EXECUTABLE}")
# pybind11 hides its symbols; the library is static and linked into executables.
set_target_properties(resbed_python PROPERTIES CXX_VISIBILITY_PRESET hidden)
