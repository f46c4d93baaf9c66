# PNG and TIFF files compile to ERD_E_UNSUPPORTED stubs without their
# libraries (ERD_HAVE_PNG / ERD_HAVE_TIFF in erd_config.h). A decoder needs
# images and their writers; reading and comparing images is encoder-side.
decoder_sources += files('image.c', 'write.c', 'pnm_write.c', 'png_write.c', 'tiff_write.c')
encoder_sources += files('read.c', 'pnm_read.c', 'png_read.c', 'tiff_read.c', 'image_metrics.c')
