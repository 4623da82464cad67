hns_module(render SOURCES gl_context.cpp scene_renderer.cpp seeker_maps.cpp views.cpp
  DEPS hns_eval PkgConfig::OSMESA opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
