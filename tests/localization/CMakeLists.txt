# Unit tests of the localization library (scan matching against the map).
lookout_add_gtests(localization LIBS lookout_localization)
