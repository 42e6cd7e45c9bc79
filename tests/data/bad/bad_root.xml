<world>
  <camera/>
</world>
