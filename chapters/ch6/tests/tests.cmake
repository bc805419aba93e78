# ch6_inprocess: the §6.5 closed loop in one process (containment_harness.hpp).
# Lives under tests/ so that a folder-globbing chapter build (every *.cpp of
# chapters/ch6 except tests/ into resbed_ch6) does not pick up its main().
if(NOT TARGET ch6_inprocess)
  add_executable(ch6_inprocess ${CMAKE_CURRENT_LIST_DIR}/ch6_inprocess.cpp)
  target_link_libraries(ch6_inprocess PRIVATE resbed_ch6 CLI11::CLI11)
endif()
