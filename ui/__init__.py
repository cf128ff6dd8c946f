"""Streamlit-only pieces shared by the app's pages.

* :mod:`ui.loaders`: cached loaders (``st.cache_data``) that parse a clip once per server.
* :mod:`ui.reference`: the reference walk of this browser session (``st.session_state``), the
  picker that chooses it, and the upload path that keeps the previous walk when a file is bad.
* :mod:`ui.params`: the settings a page keeps in the URL (``st.query_params``) so a link
  reproduces the page.

The logic lives in :mod:`walkfit`; nothing here computes a walk or runs a search by itself.
"""
