# Builds the dashboard's single page: index.html with style.css and app.js put inline (so one
# request, one token check, nothing from the network), as a C++ source file.
#   cmake -DWEB_DIR=... -DOUTPUT=... -P embed_page.cmake
file(READ ${WEB_DIR}/index.html html)
file(READ ${WEB_DIR}/style.css css)
file(READ ${WEB_DIR}/app.js js)
string(REPLACE "/*@STYLE@*/" "${css}" html "${html}")
string(REPLACE "/*@SCRIPT@*/" "${js}" html "${html}")
file(WRITE ${OUTPUT}.html "${html}")
file(READ ${OUTPUT}.html hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
file(WRITE ${OUTPUT}
     "// Generated from dashboard/web/ by embed_page.cmake; do not edit.\n"
     "#include <string_view>\n"
     "namespace lookout::dashboard {\n"
     "namespace {\nconst unsigned char kPage[] = {${bytes} 0};\n}\n"
     "std::string_view page_html() { return {reinterpret_cast<const char*>(kPage), ${size}}; }\n"
     "}  // namespace lookout::dashboard\n")
