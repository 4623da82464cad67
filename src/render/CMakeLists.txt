# The observation floor: it draws what sim holds and includes nothing above sim and data.
hns_module(render SOURCES gl_context.cpp scene_renderer.cpp seeker_maps.cpp observer.cpp
  DEPS hns_sim PkgConfig::OSMESA opencv_core opencv_imgproc)
