"""walkfit's Streamlit app: ``streamlit run app.py``."""
import streamlit as st

st.set_page_config(page_title="walkfit", layout="wide")
st.title("walkfit")
st.write("Fit a procedural walk to motion capture by hill climbing and simulated annealing "
         "(Liang & Li). The pages are being built.")
