a4d_test(imu_readers_test LIBS attention4d::recordings attention4d::localization ZLIB::ZLIB)
a4d_test(recording_readers_test LIBS attention4d::recordings ZLIB::ZLIB)
a4d_test(event_readers_test LIBS attention4d::recordings)
a4d_test(pupil_player_reader_test LIBS attention4d::recordings nlohmann_json::nlohmann_json)
