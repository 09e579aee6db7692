# The core classes outside the subfolders: the ordered background queue, atomic files.
pcisph_add_test(NAME core_OrderedBackgroundQueue SOURCES OrderedBackgroundQueueTest.cpp LIBS pcisphCore
  LABELS unit)
pcisph_add_test(NAME core_AtomicFile SOURCES AtomicFileTest.cpp LIBS pcisphCore LABELS unit)
