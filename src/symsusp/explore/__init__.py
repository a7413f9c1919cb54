"""The interactive design explorer (``symsusp explore``): a local page in the browser.

:mod:`symsusp.explore.design` computes what the page shows, without a page (the chart over
the spring and the damping, one design's numbers through the command line's own code, its
frequency responses and its export); :mod:`symsusp.explore.page` lays it out as a Bokeh
document; :mod:`symsusp.explore.server` serves it on 127.0.0.1. Bokeh is the ``explore``
extra; nothing here is imported by the rest of symsusp.
"""
