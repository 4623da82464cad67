hns_module(guide SOURCES session.cpp scripted_operator.cpp planner_operator.cpp operator.cpp record.cpp window.cpp controls.cpp view.cpp
  DEPS hns_render hns_eval opencv_core opencv_imgproc opencv_highgui)
