# Pose-oblivious signature (issue 5).
list(APPEND descriptor_test_files pose_oblivious_test.cpp)
