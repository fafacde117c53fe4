# Unit tests of the VISCA protocol library (drivers/ptz_visca).
lookout_add_gtests(ptz_visca LIBS lookout_ptz_visca)
