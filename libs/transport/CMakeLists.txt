# RAII wrappers over Fast DDS. The only library that includes Fast DDS headers.
add_library(pursuit_transport
  src/participant.cpp
  src/qos.cpp
  src/shm_cleanup.cpp)
add_library(pursuit::transport ALIAS pursuit_transport)
target_include_directories(pursuit_transport PUBLIC include)
target_link_libraries(pursuit_transport
  PUBLIC fastrtps fastcdr pursuit::core
  PRIVATE pursuit::warnings)
