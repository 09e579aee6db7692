# The core classes outside the subfolders: the ordered background queue.
pcisph_add_test(NAME core_OrderedBackgroundQueue SOURCES OrderedBackgroundQueueTest.cpp LIBS pcisphCore
  LABELS unit cpu)
