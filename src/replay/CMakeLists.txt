# Looking at episodes (replay videos and frames, observation export, the render bench):
# above render and eval, which it combines.
hns_module(replay SOURCES views.cpp
  DEPS hns_render hns_eval hns_data opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
