"""What each microsim's page must show, checked the same way on the website and in
JupyterLab (the view's DOM is the same in both): one module per microsim, each with
``check(page, root)``, ``root`` the microsim's element, failing with AssertionError."""
