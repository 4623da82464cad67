# The browser page of hns guide (serve.hpp). transport.cpp alone includes websocketpp,
# which does not build as C++20: it is its own C++17 library.
find_path(HNS_WEBSOCKETPP_DIR websocketpp/server.hpp)
find_path(HNS_ASIO_DIR asio.hpp)
if(NOT HNS_WEBSOCKETPP_DIR OR NOT HNS_ASIO_DIR)
  message(FATAL_ERROR "hns guide --serve needs websocketpp and standalone asio: apt-get install libwebsocketpp-dev libasio-dev (scripts/setup does)")
endif()
add_library(hns_serve_transport STATIC transport.cpp)
target_include_directories(hns_serve_transport SYSTEM PRIVATE ${HNS_WEBSOCKETPP_DIR} ${HNS_ASIO_DIR})
set_target_properties(hns_serve_transport PROPERTIES CXX_STANDARD 17)
target_compile_definitions(hns_serve_transport PRIVATE ASIO_STANDALONE)
target_link_libraries(hns_serve_transport PUBLIC Threads::Threads)

# The pages (the participant's, the experimenter's) ship inside the binary: no build step, no CDN.
file(READ page.html HNS_PAGE_HTML)
file(READ experimenter.html HNS_EXPERIMENTER_HTML)
configure_file(page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS page.html experimenter.html)

hns_module(serve SOURCES participant.cpp server.cpp experimenter.cpp bench.cpp ${CMAKE_CURRENT_BINARY_DIR}/page.cpp
  DEPS hns_guide hns_serve_transport nlohmann_json::nlohmann_json opencv_imgcodecs)
