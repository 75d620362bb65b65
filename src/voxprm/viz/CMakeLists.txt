# The plots' text is DejaVu Sans, rendered by FreeType. The font file is compiled into the
# library (cmake/embed_file.cmake writes it as a byte array), so an installed voxprm reads no
# font from the system at run time.
set(VOXPRM_FONT_FILE /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf CACHE FILEPATH
    "TrueType font compiled into the viz layer for the PNG plots' text (Debian: fonts-dejavu-core)")
if(NOT EXISTS "${VOXPRM_FONT_FILE}" OR IS_DIRECTORY "${VOXPRM_FONT_FILE}")
  message(FATAL_ERROR "VOXPRM_FONT_FILE: no font file '${VOXPRM_FONT_FILE}'. Install Debian's "
                      "fonts-dejavu-core (DejaVu Sans, the PNG plots' text; scripts/setup.sh "
                      "does), or pass -DVOXPRM_FONT_FILE=<a .ttf file>")
endif()
set(font_source ${CMAKE_CURRENT_BINARY_DIR}/embedded_font.cpp)
add_custom_command(
  OUTPUT ${font_source}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${VOXPRM_FONT_FILE} -DOUTPUT=${font_source}
          -DNAMESPACE=voxprm::detail -DFUNCTION=embeddedFont
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  DEPENDS ${VOXPRM_FONT_FILE} ${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake
  COMMENT "Embedding the font ${VOXPRM_FONT_FILE} into embedded_font.cpp"
  VERBATIM)

voxprm_add_layer(viz
  SOURCES npy.cpp slice_png.cpp canvas.cpp plot.cpp ${font_source}
  PUBLIC_DEPS voxprm::voxel
  PRIVATE_DEPS PNG::PNG Freetype::Freetype)
