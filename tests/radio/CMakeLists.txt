uabs_add_test(test_radio SOURCES test_channel.cpp test_channel_registry.cpp test_packets.cpp LIBS uabs_radio)
